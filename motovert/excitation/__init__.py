"""Road excitation: what the road does to the wheels (pure numpy/scipy, no control layer).

* :mod:`~motovert.excitation.iso8608`: the ISO 8608 road classes and spectra;
* :mod:`~motovert.excitation.synthesis`: random profiles with those spectra (harmonic
  superposition, shaping filter, the two wheels);
* :mod:`~motovert.excitation.profile`: the road-profile interface; the analytic shapes
  (:mod:`~motovert.excitation.shapes`), measured samples and their CSV files
  (:mod:`~motovert.excitation.samples`), the ISO random road as a profile
  (:mod:`~motovert.excitation.random_road`), profiles from plain descriptions
  (:mod:`~motovert.excitation.spec`) and what each wheel sees
  (:mod:`~motovert.excitation.wheels`).

The public paths :mod:`motovert.road` and :mod:`motovert.profiles` re-export them.
"""
