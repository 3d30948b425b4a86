pipeline: range_demo
doc: The example plugin behind the synthetic camera.
stages:
  source:
    use: synthetic
    params: { frames: 5 }
  near:
    use: range_filter
    inputs: { cloud: source.cloud }
    params: { min_range: 0.5, max_range: 3.0 }
