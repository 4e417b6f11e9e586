#pragma once
// Overloaded{lambdas...}: the usual visitor helper for std::visit over TaskConfig.
namespace setik::detail {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace setik::detail
