"""Real suspension hardware: damper and spring curves, bump stops, and their linearisation."""
