#pragma once
// Every experiment key as a root attribute named "section.key" (docs/output-format.md): the
// values a run used. Written by `vanedem run` and by `vanedem import lammps`.
#include "h5_writer.hpp"
#include "params.hpp"

namespace vanedem {

inline void write_parameters(H5Writer& h5, const Params& p) {
  for (const ParamKey& key : param_keys())
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(p.*member)>;
          if constexpr (std::is_same_v<T, bool>)
            h5.attribute(key.name, static_cast<long long>(p.*member ? 1 : 0));
          else
            h5.attribute(key.name, p.*member);
        },
        key.member);
}

}  // namespace vanedem
