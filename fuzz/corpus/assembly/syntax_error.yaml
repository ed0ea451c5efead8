# expect: 5:3: YAML syntax error
name: broken
components:
  - name: a
  kind: [part
