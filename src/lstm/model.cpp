// Explicit instantiations of phm::lstm::Model for float and double (compiled once, here).
#include <phm/lstm/model_impl.hpp>

namespace phm::lstm {

template class Model<double>;
template class Model<float>;
template void make_batch<double>(const SequenceSet&, const std::vector<Index>&, std::size_t, std::size_t,
                                 Batch<double>&);
template void make_batch<float>(const SequenceSet&, const std::vector<Index>&, std::size_t, std::size_t,
                                Batch<float>&);
template double loss_value<double>(const VectorX<double>&, const VectorX<double>&, Loss);
template float loss_value<float>(const VectorX<float>&, const VectorX<float>&, Loss);

}  // namespace phm::lstm
