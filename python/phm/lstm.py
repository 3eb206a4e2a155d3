"""phm.lstm (paper §6): Model (float64) / Model32 (float32) with torch.nn.LSTM semantics and a
Linear(H, 1) head; state_dict() uses PyTorch's names and shapes ("lstm.weight_ih_l0", ...,
"head.weight", "head.bias"); train(model, train, validation, ..., callback=f) calls f(epoch_dict)
after every epoch and stops when it returns a truthy value."""
import numpy as np

from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.lstm) + ["load_torch_state_dict"]


def load_torch_state_dict(model, state_dict):
    """Load a dict of torch tensors or arrays (e.g. torch's nn.Module.state_dict()) into `model`."""
    arrays = {}
    for name, value in state_dict.items():
        if hasattr(value, "detach"):
            value = value.detach().cpu().numpy()
        arrays[name] = np.asarray(value, dtype=np.float64)
    model.load_state_dict(arrays)
    return model
