"""The shared validators of motovert._validate: one wording of a bad speed or frequency array.

The road spectra, the weighting filters, the frequency response, the ride, the wheelbase
delay, the road of a simulation and the report all check a forward speed and frequency
arrays through the same two functions, so the same mistake reads the same everywhere.
"""

import re

import numpy as np
import pytest

from motovert._validate import check_frequencies, check_speed
from motovert.comfort import weighting_magnitude
from motovert.errors import InputError
from motovert.frequency import frequency_response
from motovert.lti import single_road_state_space
from motovert.profiles import CosineBump
from motovert.ride import ride_response
from motovert.road import temporal_psd
from motovert.simulate import RoadSignals

SPEED_ZERO = "forward speed V must be > 0 [m/s], got 0.0"


@pytest.mark.parametrize("call", [
    lambda: check_speed(0.0),
    lambda: temporal_psd(1.0, 0.0, "C"),
    lambda: frequency_response("quarter_car", freq_hz=[1.0], speed=0.0),
    lambda: ride_response("quarter_car", speed=0.0),
    lambda: single_road_state_space("motorcycle", speed=0.0),
    lambda: RoadSignals(CosineBump(0.01, 0.5), 0.0, ["road"]),
], ids=["validator", "road", "frequency", "ride", "lti", "simulate"])
def test_a_zero_speed_reads_the_same_everywhere(call):
    with pytest.raises(InputError, match=re.escape(SPEED_ZERO)):
        call()


def test_check_frequencies_names_the_array_its_unit_and_the_bound():
    assert check_frequencies([0.0, 2.0], allow_zero=True).tolist() == [0.0, 2.0]
    cases = [([], {}, "frequency f must not be empty [Hz]"),
             ([1.0, np.nan], {}, "frequency f must be finite [Hz]"),
             ([0.0, 1.0], {}, "frequency f must be > 0 [Hz], got min 0.0"),
             ([-1.0], {"allow_zero": True}, "frequency f must be >= 0 [Hz], got min -1.0")]
    for values, kw, message in cases:
        with pytest.raises(InputError, match=re.escape(message)):
            check_frequencies(values, **kw)
    with pytest.raises(InputError, match=re.escape("spatial frequency n must be > 0 "
                                                   "[cycles/m], got min -0.5")):
        check_frequencies([-0.5], "spatial frequency n", "cycles/m")


@pytest.mark.parametrize(("call", "message"), [
    (lambda: temporal_psd([1.0, np.inf], 20.0, "C"), "frequency f must be finite [Hz]"),
    (lambda: weighting_magnitude("Wk", [1.0, np.nan]), "frequency f must be finite [Hz]"),
    (lambda: frequency_response("quarter_car", freq_hz=[1.0, np.nan]),
     "frequency grid freq_hz must be finite [Hz]"),
    (lambda: ride_response("quarter_car", freq_hz=[1.0, np.nan, 3.0]),
     "ride frequency grid freq_hz must be finite [Hz]"),
    (lambda: ride_response("quarter_car", freq_hz=[0.0, 1.0, 3.0]),
     "ride frequency grid freq_hz must be > 0 [Hz], got min 0.0"),
], ids=["road", "weighting", "frequency", "ride-nan", "ride-zero"])
def test_frequency_arrays_are_checked_by_the_one_validator(call, message):
    with pytest.raises(InputError, match=re.escape(message)):
        call()
