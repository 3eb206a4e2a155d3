#!/usr/bin/python3
"""Generate tests/data/lstm/torch_reference.json with Debian's PyTorch (run with /usr/bin/python3).

Two cases, float64 throughout:
  * "stacked_ragged": nn.LSTM(5, 4, num_layers=2, batch_first=True) + nn.Linear(4, 1) + sigmoid,
    a batch of 3 sequences of lengths 6, 4, 2 fed through pack_padded_sequence (the head reads
    h_n of the last layer, i.e. each sequence's last valid step), MSE loss; Adam(lr=0.01) for 3
    steps on the same batch with clip_grad_norm_(max_norm=0.05) so that clipping is active.
  * "single_identity": nn.LSTM(2, 3) + nn.Linear(3, 1) (identity head), 4 sequences of length 5,
    MSE; Adam(lr=0.02, weight_decay=0.1, amsgrad=True) for 3 steps, clip_grad_norm_(max_norm=10).
For each case: the initial state_dict, inputs, targets, predictions, loss, every gradient, the
pre-clip norms and the state_dict after the 3 steps.
"""
import json
import os

import torch
from torch import nn
from torch.nn.utils.rnn import pack_padded_sequence


class Net(nn.Module):
    def __init__(self, f, h, layers, sigmoid):
        super().__init__()
        self.lstm = nn.LSTM(f, h, num_layers=layers, batch_first=True)
        self.head = nn.Linear(h, 1)
        self.sigmoid = sigmoid

    def forward(self, x, lengths):
        packed = pack_padded_sequence(x, torch.tensor(lengths), batch_first=True, enforce_sorted=False)
        _, (h_n, _) = self.lstm(packed)
        y = self.head(h_n[-1]).squeeze(1)
        return torch.sigmoid(y) if self.sigmoid else y


def sd(net):
    return {k: v.detach().tolist() for k, v in net.state_dict().items()}


def case(seed, f, h, layers, sigmoid, lengths, adam_kwargs, max_norm):
    torch.manual_seed(seed)
    net = Net(f, h, layers, sigmoid).double()
    b, t = len(lengths), max(lengths)
    x = torch.randn(b, t, f, dtype=torch.float64)
    for i, n in enumerate(lengths):
        x[i, n:] = 0.0
    target = torch.rand(b, dtype=torch.float64)
    out = {"config": {"input_size": f, "hidden_size": h, "num_layers": layers,
                      "output_activation": "sigmoid" if sigmoid else "identity"},
           "initial": sd(net),
           "inputs": [x[i, :n].tolist() for i, n in enumerate(lengths)],
           "targets": target.tolist(),
           "adam": adam_kwargs, "max_norm": max_norm}
    opt = torch.optim.Adam(net.parameters(), **adam_kwargs)
    norms = []
    for step in range(3):
        opt.zero_grad()
        y = net(x, lengths)
        loss = nn.functional.mse_loss(y, target)
        loss.backward()
        if step == 0:
            out["predictions"] = y.detach().tolist()
            out["loss"] = loss.item()
            out["gradients"] = {k: p.grad.detach().tolist() for k, p in net.named_parameters()}
        norms.append(torch.nn.utils.clip_grad_norm_(net.parameters(), max_norm).item())
        opt.step()
    out["pre_clip_norms"] = norms
    out["after_3_steps"] = sd(net)
    return out


if __name__ == "__main__":
    torch.set_num_threads(1)
    doc = {
        "generator": "tests/data/lstm/make_reference.py, torch " + torch.__version__,
        "stacked_ragged": case(7, 5, 4, 2, True, [6, 4, 2], {"lr": 0.01}, 0.05),
        "single_identity": case(11, 2, 3, 1, False, [5, 5, 5, 5],
                                {"lr": 0.02, "weight_decay": 0.1, "amsgrad": True}, 10.0),
    }
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "torch_reference.json")
    with open(path, "w") as fh:
        json.dump(doc, fh)
    print("wrote", path)
