# The whole GeoTet method as a Makefile: surfaces, seeds and sizes in; the
# validation report, the oriented and labelled complex, the mesh, the quality
# report with its plots, the FLAC3D grid, the VTU and a picture out.
#
#   make -C examples -j2                  # the bundled faulted model, into examples/out
#   make -C examples MODEL=my.ts SEEDS=my.seeds SIZES='--cell-size 20' OUT=/tmp/run
#   make -C examples MODEL='h1.vtp h2.vtp fault.ts' CONFORM='--box auto' SEEDS=my.seeds
#   make -C examples claudius             # Claudius from ../shared/data, conformed first
#
# With CONFORM (geo-conform's options, a box among them), the surfaces (MODEL
# may be several files) go through geo-conform first, with its report in
# $(OUT)/conform.txt; the validation, orientation and what follows work on the
# conformed complex.
#
# Touching the seeds rebuilds from labelling on; touching the model rebuilds
# everything. Changing SIZES alone does not remesh: make -B, or remove
# $(OUT)/model.mesh. Every tool writes its output to a temporary file and
# renames it into place, so a failed or interrupted step leaves no target and
# make stops there; an invalid model stops at geo-validate, with its report.

BIN   ?= ../build/bin
# The bundled model: a faulted block of five layers, two of them thin (2 m in a
# 60 m box), as an OBJ with one group per surface (from testdata/faulted.gtc).
MODEL ?= faulted/faulted.obj
SEEDS ?= faulted/faulted.seeds
SIZES ?= --cell-size 12
MESH_OPTIONS ?= --threads 1
CONFORM ?=
ORIENT ?= --up
LABEL ?=
QUALITY ?=
RENDER ?= python3 $(dir $(lastword $(MAKEFILE_LIST)))../scripts/render_mesh.py
OUT   ?= out

.DELETE_ON_ERROR:
.PHONY: all clean claudius

# What the validation and the orientation read: the model, or its conformed complex.
ifneq ($(strip $(CONFORM)),)
SURFACES := $(OUT)/conformed.gtc
else
SURFACES := $(MODEL)
endif

all: $(OUT)/model.f3grid $(OUT)/model.vtu $(OUT)/quality.txt $(OUT)/quality.json $(OUT)/model.svg

$(OUT):
	mkdir -p $@

# 0. With CONFORM: a modeller's surfaces made a valid complex (the report of
#    every change in conform.txt).
$(OUT)/conformed.gtc: $(MODEL) | $(OUT)
	$(BIN)/geo-conform $(CONFORM) $(MODEL) --report $(OUT)/conform.txt -o $@

# 1. The surfaces must form a valid complex. The report is kept; when the
#    model is invalid it is printed and make stops (exit 1) with no target.
$(OUT)/validate.txt: $(SURFACES) | $(OUT)
	@$(BIN)/geo-validate $(SURFACES) > $@.tmp || { cat $@.tmp; rm -f $@.tmp; \
	  echo "make: the model is not a valid surface complex: fix what the report above lists" >&2; exit 1; }
	@mv $@.tmp $@
	@echo "geo-validate: $(SURFACES): valid (report in $@)"

# 2. Orientation (horizons and faults up, walls +x/+y).
$(OUT)/oriented.gtc: $(SURFACES) $(OUT)/validate.txt
	$(BIN)/geo-orient $(ORIENT) $(SURFACES) -o $@

# 3. Subdomain pairs and strata names from the seeds.
$(OUT)/labelled.gtc: $(OUT)/oriented.gtc $(SEEDS)
	$(BIN)/geo-label $(OUT)/oriented.gtc --seeds $(SEEDS) $(LABEL) -o $@

# 4. The tetrahedral mesh.
$(OUT)/model.mesh: $(OUT)/labelled.gtc
	$(BIN)/geo-mesh $(SIZES) $(MESH_OPTIONS) $(OUT)/labelled.gtc -o $@

# 5. Quality, with the paper's histograms as SVG and the fidelity to the model
#    (every stratum's volume within 1 percent).
$(OUT)/quality.txt: $(OUT)/model.mesh $(OUT)/labelled.gtc
	$(BIN)/geo-quality $(OUT)/model.mesh --against $(OUT)/labelled.gtc $(QUALITY) --plot $(OUT)/plots -o $@
$(OUT)/quality.json: $(OUT)/model.mesh $(OUT)/labelled.gtc
	$(BIN)/geo-quality $(OUT)/model.mesh --against $(OUT)/labelled.gtc $(QUALITY) --format json -o $@

# 6. FLAC3D and ParaView, and a picture of the mesh coloured by stratum.
$(OUT)/model.f3grid: $(OUT)/model.mesh
	$(BIN)/mesh2flac3d $(OUT)/model.mesh -o $@
$(OUT)/model.vtu: $(OUT)/model.mesh
	$(BIN)/mesh2vtu $(OUT)/model.mesh -o $@ --surfaces $(OUT)/surfaces.vtp
$(OUT)/model.svg: $(OUT)/model.mesh
	$(RENDER) $(OUT)/model.mesh -o $@ --explode 0.12 --title "$(notdir $(MODEL)): the mesh by stratum, strata lifted apart"

# Claudius (Loop3D's implicit benchmark, GemPy's surfaces, in ../shared/data):
# four horizons and the fault crossing each other and stopping short of the
# box; the strata west of the fault named by claudius/claudius.seeds, the
# fault blocks and carbonate build-ups cell_N. At these sizes the small
# build-up cells below horizon D, where it meets the fault at small angles,
# come out up to 6.2 percent short in volume (the four seeded strata within
# 0.2 percent), so the quality gate on volumes is 7 percent here.
CLAUDIUS ?= ../../shared/data/claudius
CLAUDIUS_SIZES ?= --cell-size 150 --facet-size 150 --facet-distance 20 --edge-size 150 --edge-min-size 10
claudius:
	@[ -e $(CLAUDIUS)/Claudius_surfaces_0.vtp ] || { echo "make: $(CLAUDIUS) is absent (CLAUDIUS=folder)" >&2; exit 1; }
	$(MAKE) MODEL="$(foreach i,0 1 2 3 4,$(CLAUDIUS)/Claudius_surfaces_$(i).vtp)" \
	  CONFORM='--box 548800,7816600,-11010,552500,7822000,-8400' ORIENT='--up --outward' LABEL=--auto-name \
	  SEEDS=claudius/claudius.seeds SIZES="$(CLAUDIUS_SIZES)" QUALITY='--max-volume-error 0.07' OUT=$(OUT)-claudius

clean:
	rm -rf $(OUT) $(OUT)-claudius
