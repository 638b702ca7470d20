"""Stage `data`: demonstrations (ARCTIC, DexMachina-processed, synthetic) and articulated object assets."""
