pipeline: x
stages:
  [a, b]:
    use: synthetic
  ? { c: 1 }
  : use: synthetic
  ~:
    use: synthetic
  s:
    use: synthetic
    params: { [frames]: 3, 7: 1 }
