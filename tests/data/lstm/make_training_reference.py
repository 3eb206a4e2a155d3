#!/usr/bin/python3
"""Generate tests/data/lstm/torch_training_reference.json with Debian's PyTorch: a whole training
run, the reference scenario's loop at a small size, for tests/lstm/torch_training_test.cpp.

Model nn.LSTM(3, 4, batch_first=True) + nn.Linear(4, 1) + sigmoid, float64, torch's default
initialisation (seed 5). 24 training and 8 validation sequences of 5 frames; target = sigmoid of
the last frame's first feature plus a little of the mean of the second. Loop per epoch (no
shuffling, the file order): batches of 8 in order, MSE (mean), backward, clip_grad_norm_(1.0),
Adam(lr = 0.05); then the validation MSE; early stopping with patience 3 (improvement = a lower
validation loss), at most 40 epochs (it stops after 12, best 9), the best epoch's weights restored at the end.
Recorded: the initial and final state_dict, the data, and per epoch the train loss (mean of the
batch losses weighted by batch size), the validation loss and the mean pre-clip gradient norm.
Run: /usr/bin/python3 tests/data/lstm/make_training_reference.py  (torch 1.13, CPU, 1 thread)
"""
import copy
import json
import os

import torch
from torch import nn

F, H, T, N_TRAIN, N_VAL, BATCH, EPOCHS, PATIENCE, LR, CLIP = 3, 4, 5, 24, 8, 8, 40, 3, 0.05, 1.0


class Net(nn.Module):
    def __init__(self):
        super().__init__()
        self.lstm = nn.LSTM(F, H, batch_first=True)
        self.head = nn.Linear(H, 1)

    def forward(self, x):
        _, (h_n, _) = self.lstm(x)
        return torch.sigmoid(self.head(h_n[-1]).squeeze(1))


def sd(net):
    return {k: v.detach().tolist() for k, v in net.state_dict().items()}


def main():
    torch.set_num_threads(1)
    torch.manual_seed(5)
    net = Net().double()
    x = torch.randn(N_TRAIN + N_VAL, T, F, dtype=torch.float64)
    y = torch.sigmoid(2.0 * x[:, -1, 0] + 0.5 * x[:, :, 1].mean(1))
    xt, yt, xv, yv = x[:N_TRAIN], y[:N_TRAIN], x[N_TRAIN:], y[N_TRAIN:]
    doc = {"generator": "tests/data/lstm/make_training_reference.py, torch " + torch.__version__,
           "config": {"input_size": F, "hidden_size": H, "num_layers": 1, "output_activation": "sigmoid"},
           "options": {"batch": BATCH, "max_epochs": EPOCHS, "patience": PATIENCE, "lr": LR, "clip": CLIP},
           "initial": sd(net), "train_inputs": xt.tolist(), "train_targets": yt.tolist(),
           "validation_inputs": xv.tolist(), "validation_targets": yv.tolist()}
    opt = torch.optim.Adam(net.parameters(), lr=LR)
    best, best_state, best_epoch, waited, history = float("inf"), None, 0, 0, []
    for epoch in range(1, EPOCHS + 1):
        loss_sum, norm_sum, batches = 0.0, 0.0, 0
        for start in range(0, N_TRAIN, BATCH):
            xb, yb = xt[start:start + BATCH], yt[start:start + BATCH]
            opt.zero_grad()
            loss = nn.functional.mse_loss(net(xb), yb)
            loss.backward()
            norm_sum += torch.nn.utils.clip_grad_norm_(net.parameters(), CLIP).item()
            opt.step()
            loss_sum += loss.item() * xb.shape[0]
            batches += 1
        with torch.no_grad():
            val = nn.functional.mse_loss(net(xv), yv).item()
        history.append({"epoch": epoch, "train_loss": loss_sum / N_TRAIN, "validation_loss": val,
                        "gradient_norm": norm_sum / batches})
        if val < best:
            best, best_state, best_epoch, waited = val, copy.deepcopy(net.state_dict()), epoch, 0
        else:
            waited += 1
            if waited >= PATIENCE:
                break
    net.load_state_dict(best_state)
    doc["history"] = history
    doc["best_epoch"] = best_epoch
    doc["final"] = sd(net)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "torch_training_reference.json")
    with open(path, "w") as f:
        json.dump(doc, f)
        f.write("\n")
    print(len(history), "epochs, best", best_epoch)


if __name__ == "__main__":
    main()
