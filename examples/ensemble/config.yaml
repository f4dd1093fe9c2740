# The ensemble: every model below at every size variant, meshed, checked and
# converted. A model is a list of surface files (any format the tools read)
# and a seeds file naming its strata; `conform` (geo-conform's options, a box
# among them) runs geo-conform first, for surfaces as a modeller exports them.
# Paths are relative to the folder snakemake runs in (--directory).
bin: ../../build/bin        # the tools; an installed suite: /usr/bin
threads: 2                  # geo-mesh's threads per job (1: the same bytes every run)
mem_mb: 2000                # memory per meshing job, for the scheduler
gates:                      # geo-quality --require, per mesh: failed gates show in the summary
  - min_dihedral>=10
  - radius_ratio.p5>=0.3
models:
  faulted:
    surfaces: [../faulted/faulted.obj]
    seeds: ../faulted/faulted.seeds
  layercake:
    surfaces: [../layercake/layercake.obj]
    seeds: ../layercake/layercake.seeds
variants:                   # name: geo-mesh's size options
  coarse: --cell-size 12
  fine: --cell-size 6
