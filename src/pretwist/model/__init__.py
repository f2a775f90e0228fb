"""The model: the beam, its ends and laws, the loads, and the operator they define (written once)."""
