total_semantic_labels: 3
label_names:
  - {label: 1, name: table}
  - {label: two, name: mug}
