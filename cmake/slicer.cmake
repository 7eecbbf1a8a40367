fabsynth_module(slicer fabsynth_core)
