"""The solvers of the operator: statics, the Galerkin and transfer eigen-solvers, the modes they give."""
