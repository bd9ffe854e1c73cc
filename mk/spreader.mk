# Beyond the paper: the spreader example (experiments/spreader.toml) and its landing plot.
#   make spreader   -> figures/out/spreader.png and .pdf
# Included by the top Makefile after mk/figures.mk (whose rule builds build/mk/<exp>.mk).

ifeq ($(filter clean clean-runs clean-figures,$(MAKECMDGOALS)),)
-include build/mk/spreader.mk
endif

.PHONY: spreader
spreader_RUNS = $(spreader_EXPERIMENT_RUNS)  # for the "[k/n runs done]" lines
spreader: figures/out/spreader.png

figures/out/spreader.png figures/out/spreader.pdf &: figures/spreader_plot.py figures/spreader.py \
    figures/style.py figures/vanedem_data.py $(spreader_EXPERIMENT_RUNS)
	@mkdir -p figures/out
	$(PY) figures/spreader_plot.py
