label_names:
  - {label: 1, name: table}
other: 3
label_names:
  - {label: 2, name: mug}
