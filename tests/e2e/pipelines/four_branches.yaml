# Four stateful branches off one source, joined pairwise and written by one sink each:
# the thread-count invariance test runs it at 1, 2 and 8 threads and compares the files.
pipeline: four_branches
doc: test graph for the executor
threads: 2
stages:
  source:
    use: counter_source
    params: { count: 40, start: 1 }
  a:
    use: accumulate
    inputs: { value: source.value }
    params: { gain: 1, delay_ms: 1 }
  b:
    use: accumulate
    inputs: { value: source.value }
    params: { gain: 2 }
  c:
    use: accumulate
    inputs: { value: source.value }
    params: { gain: 3, delay_ms: 1 }
  d:
    use: accumulate
    inputs: { value: source.value }
    params: { gain: 5 }
  ab:
    use: add
    inputs: { a: a.value, b: b.value }
  cd:
    use: add
    inputs: { a: c.value, b: d.value }
  total:
    use: add
    inputs: { a: ab.sum, b: cd.sum }
  sink_a:
    use: text_sink
    inputs: { value: a.value }
    params: { path: a.txt }
  sink_d:
    use: text_sink
    inputs: { value: d.value }
    params: { path: d.txt }
  sink_total:
    use: text_sink
    inputs: { value: total.sum }
    params: { path: total.txt }
