// The one list of controllers. Everything that names controllers is built from it: the
// registry (MakeController, ControllerNames), the `controllers:` section of a scenario, `wmr
// list`, and through `wmr list --json` the tools' names, order, colours and search spaces.
// Adding a controller: its file pair in this folder, one line below, one line in CMakeLists.txt
// (docs/ADDING_A_CONTROLLER.md). The order is the display order of tables and figures.
#pragma once

#include <tuple>

#include "abhsmc.h"
#include "ahftsmc.h"
#include "hfsmac.h"
#include "hsmc.h"
#include "kanayama.h"

namespace wmr {

template <class... C>
struct ControllerList {};

using Controllers = ControllerList<Ahftsmc, Hfsmac, Abhsmc, Hsmc, Kanayama>;

// Every listed controller's parameters, by controller type: s.controllers.Get<Hsmc>().c1.
template <class List>
struct ParamsOf;
template <class... C>
struct ParamsOf<ControllerList<C...>> {
  std::tuple<typename C::Params...> params;
  template <class T>
  typename T::Params& Get() { return std::get<typename T::Params>(params); }
  template <class T>
  const typename T::Params& Get() const { return std::get<typename T::Params>(params); }
};
using ControllersSpec = ParamsOf<Controllers>;

// Calls f(tag) for every controller in list order, tag a null C* (use decltype to get C).
template <class F, class... C>
void ForEachController(ControllerList<C...>, F&& f) {
  (f(static_cast<C*>(nullptr)), ...);
}
template <class F>
void ForEachController(F&& f) {
  ForEachController(Controllers{}, std::forward<F>(f));
}

}  // namespace wmr
