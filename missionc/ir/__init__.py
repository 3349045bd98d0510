"""Frozen intermediate representations passed between the pipeline's stages."""
