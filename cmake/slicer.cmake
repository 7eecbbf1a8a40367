fabsynth_module(slicer fabsynth_core embree3)
