"""Analyses on a built model: modes, frequency response, random-road ride, comfort, batches
and sensitivities."""
