# expect: 3:13: components: the assembly has no components
name: empty_components
components: []
