label_names:
  - {label: 1, name: table}
  - {label: 1, name: desk}
