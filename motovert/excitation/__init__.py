"""Road excitation: ISO 8608 spectra, profile synthesis, deterministic profiles and recorded samples."""
