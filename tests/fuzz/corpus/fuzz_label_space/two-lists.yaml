label_names:
  - {label: 1, name: a}
x: 1
label_names:
  - {label: 2, name: b}
