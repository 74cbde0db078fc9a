"""Analyses on a built model: frequency response, random-road ride, comfort, batches and studies.

* :mod:`~motovert.analysis.plant`: one evaluation interface for a model or a state space;
* :mod:`~motovert.analysis.frequency`: frequency responses and transmissibilities;
* :mod:`~motovert.analysis.ride`: the random-road ride (entry points), with its spectral
  core (:mod:`~motovert.analysis.ride_spectral`), the Lyapunov cross-check
  (:mod:`~motovert.analysis.ride_lyapunov`), the checked inputs and shared metrics
  (:mod:`~motovert.analysis.ride_setup`) and the result objects
  (:mod:`~motovert.analysis.ride_results`);
* :mod:`~motovert.analysis.weighting`: the ISO 2631-1 frequency weightings;
* :mod:`~motovert.analysis.comfort`: the comfort point, reactions, time-signal comfort;
* :mod:`~motovert.analysis.modal_batch` and :mod:`~motovert.analysis.ride_batch`: the modes
  and the ride metrics of many parameter sets at once (the ride's closed-form variances in
  :mod:`~motovert.analysis.ride_analytic`).

The public paths :mod:`motovert.frequency`, :mod:`motovert.ride` and
:mod:`motovert.comfort` re-export them.
"""
