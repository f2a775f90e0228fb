"""Reference solvers for the tests: independent of pretwist's own numerics (an FE model, a shooting
solver, the uniform beam's closed forms, a direct-modal comparison) and the adversarial beams."""
