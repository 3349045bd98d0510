"""STL: lowering the mission to the paper's formula, exact and smooth robustness."""
