# expect: 1:1: empty file
# nothing but comments
