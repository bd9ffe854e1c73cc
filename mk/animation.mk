# Fig. 2 as an animation: figures/out/fig02.gif (figures/fig02_anim.py, matplotlib's PillowWriter,
# Debian's python3-pil). Included by the top Makefile after mk/figures.mk, whose FIGURE_OUT,
# FIGURE_LIBS and fig02_RUNS (the fig02 run) it uses.
#
#   make fig02-anim       the animation, and the run it needs
#   make figures          draws it too

.PHONY: fig02-anim
fig02-anim: $(FIGURE_OUT)/fig02.gif
figures: $(FIGURE_OUT)/fig02.gif

$(FIGURE_OUT)/fig02.gif: figures/fig02_anim.py $(FIGURE_LIBS) $(fig02_RUNS)
	@mkdir -p $(FIGURE_OUT)
	$(PY) figures/fig02_anim.py
