label_names:
other: 3
