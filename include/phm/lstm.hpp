// phm::lstm — PyTorch-exact LSTM regressor trained by backpropagation through time (paper §6).
//
//   SequenceSet / make_sequences / chronological_split   sequences of frames with one target each
//   Model<Scalar>                                         stacked LSTM + dense(1) (+ sigmoid), forward & BPTT
//   Adam<Scalar>, clip_grad_norm                          torch.optim.Adam and clip_grad_norm_
//   train()                                               mini-batch training with early stopping
//   to_json / model_from_json / save / load               state_dict-compatible JSON
// See docs/lstm.md.
#ifndef PHM_LSTM_HPP
#define PHM_LSTM_HPP

#include <phm/lstm/adam.hpp>
#include <phm/lstm/loss.hpp>
#include <phm/lstm/model.hpp>
#include <phm/lstm/optimizer.hpp>
#include <phm/lstm/sequence_csv.hpp>
#include <phm/lstm/sequence_set.hpp>
#include <phm/lstm/state_dict.hpp>
#include <phm/lstm/trainer.hpp>

#endif  // PHM_LSTM_HPP
