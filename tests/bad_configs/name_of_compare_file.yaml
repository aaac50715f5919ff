# expect: :2: name: must not be 'table.md': wmr compare writes a file of that name
name: table.md
