"""phm.cwt (paper §6): the continuous wavelet transform planned once per signal length and scale
set. Cwt works in float64, Cwt32 in float32; transform() returns a Scalogram (complex N x S
coefficients, scales, frequencies, cone of influence), frames() the pooled log(1 + |W|) windows."""
import numpy as np

from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.cwt) + ["cwt"]


def cwt(signal, scales, sampling_rate=1000.0, **options):
    """One-shot transform of a 1-D signal (float32 input stays float32): returns the Scalogram."""
    x = np.asarray(signal)
    if x.ndim != 1:
        raise ValueError(f"signal must be 1-D, got shape {x.shape}")
    transform = (_core.cwt.Cwt32 if x.dtype == np.float32 else _core.cwt.Cwt)(
        x.shape[0], np.asarray(scales, dtype=np.float64), sampling_rate, **options)
    return transform.transform(x)
