"""Design studies: Monte Carlo and designs of experiments over parameter distributions."""
