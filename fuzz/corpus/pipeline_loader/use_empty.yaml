pipeline: x
stages:
  s:
    use: ''
  t:
    use:
  w:
    use: to_world
    inputs: { cloud: s.cloud, pose: t.pose }
