pipeline: x
stages:
  s: &stage
    use: synthetic
    params: { frames: 2, nested: [1, *stage] }
