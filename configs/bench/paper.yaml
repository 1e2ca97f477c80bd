# paper: the teleoperator reproductions of [TMDB] (teleop-gym reproduce NAME), each
# scored on its main run: MIF and UMIF with and without the velocity field, and UMIF
# with force reflection. Deterministic: one row each (seed 0).
version: 1
description: "the papers' teleoperator runs, scored"
groups:
  - name: paper
    kind: reproduction
    runs: [mif, mif-noassist, umif, umif-noassist, umif-reflect]
