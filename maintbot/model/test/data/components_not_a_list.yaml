# expect: 3:13: components: wrong type, expected a list
name: components_not_a_list
components: {name: base, kind: base}
