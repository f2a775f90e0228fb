"""What the modes answer: transient and harmonic responses, control, Campbell diagrams, damping."""
