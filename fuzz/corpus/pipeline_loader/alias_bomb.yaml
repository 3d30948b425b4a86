pipeline: x
l0: &l0 {a: 1, b: 2, c: 3, d: 4, e: 5, f: 6, g: 7, h: 8}
l1: &l1 {k0: *l0, k1: *l0, k2: *l0, k3: *l0, k4: *l0, k5: *l0, k6: *l0, k7: *l0}
l2: &l2 {k0: *l1, k1: *l1, k2: *l1, k3: *l1, k4: *l1, k5: *l1, k6: *l1, k7: *l1}
l3: &l3 {k0: *l2, k1: *l2, k2: *l2, k3: *l2, k4: *l2, k5: *l2, k6: *l2, k7: *l2}
l4: &l4 {k0: *l3, k1: *l3, k2: *l3, k3: *l3, k4: *l3, k5: *l3, k6: *l3, k7: *l3}
l5: &l5 {k0: *l4, k1: *l4, k2: *l4, k3: *l4, k4: *l4, k5: *l4, k6: *l4, k7: *l4}
l6: &l6 {k0: *l5, k1: *l5, k2: *l5, k3: *l5, k4: *l5, k5: *l5, k6: *l5, k7: *l5}
stages:
  s:
    use: voxel_grid
    params: { leaf: *l6 }
