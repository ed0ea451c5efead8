# expect: 2:1: assembly: wrong type, expected a mapping
- just
- a list
