#include "georeg/geo/operation.h"

#include "georeg/common/error.h"
#include "georeg/geo/proj_handle.h"

namespace georeg::geo {
namespace {

detail::PjPtr create_crs(PJ_CONTEXT* ctx, const std::string& name) {
  detail::PjPtr crs(proj_create(ctx, name.c_str()));
  if (!crs || !proj_is_crs(crs.get()))
    throw InputError(name, InputError::field("crs"),
                     "PROJ does not know this CRS (" + detail::last_error(ctx) + ")");
  return crs;
}

std::string describe_list(const std::vector<OperationInfo>& ops) {
  std::string s;
  for (const auto& op : ops) {
    s += "\n  - " + op.name;
    if (op.ballpark) s += " [ballpark]";
    if (!op.instantiable) s += " [grid missing]";
  }
  return s.empty() ? " (none)" : s;
}

}  // namespace

namespace detail {

std::vector<OperationInfo> collect_operations(PJ_CONTEXT* ctx, const std::string& source,
                                              const std::string& target, std::vector<PjPtr>* ops_out) {
  const PjPtr src = create_crs(ctx, source);
  const PjPtr dst = create_crs(ctx, target);
  FactoryPtr factory(proj_create_operation_factory_context(ctx, nullptr));
  proj_operation_factory_context_set_allow_ballpark_transformations(ctx, factory.get(), 1);
  proj_operation_factory_context_set_grid_availability_use(ctx, factory.get(),
                                                           PROJ_GRID_AVAILABILITY_USED_FOR_SORTING);
  proj_operation_factory_context_set_spatial_criterion(ctx, factory.get(),
                                                       PROJ_SPATIAL_CRITERION_PARTIAL_INTERSECTION);
  ListPtr list(proj_create_operations(ctx, src.get(), dst.get(), factory.get()));
  std::vector<OperationInfo> out;
  if (!list) return out;
  const int n = proj_list_get_count(list.get());
  for (int i = 0; i < n; ++i) {
    PjPtr op(proj_list_get(ctx, list.get(), i));
    if (!op) continue;
    OperationInfo info;
    const char* name = proj_get_name(op.get());
    info.name = name ? name : "(unnamed)";
    info.accuracy_m = proj_coordoperation_get_accuracy(ctx, op.get());
    info.ballpark = proj_coordoperation_has_ballpark_transformation(ctx, op.get()) != 0;
    info.instantiable = proj_coordoperation_is_instantiable(ctx, op.get()) != 0;
    if (info.instantiable) {
      const char* ps = proj_as_proj_string(ctx, op.get(), PJ_PROJ_5, nullptr);
      if (ps) info.proj_string = ps;
    }
    out.push_back(std::move(info));
    if (ops_out) ops_out->push_back(std::move(op));
  }
  return out;
}

std::string describe_operations(const std::vector<OperationInfo>& ops) { return describe_list(ops); }

}  // namespace detail

std::vector<OperationInfo> list_operations(const std::string& source, const std::string& target) {
  return detail::collect_operations(detail::thread_context(), source, target, nullptr);
}

OperationInfo best_exact_operation(const std::string& source, const std::string& target) {
  const auto ops = list_operations(source, target);
  for (const auto& op : ops)
    if (op.instantiable && !op.ballpark) return op;
  throw InputError(source + " -> " + target, InputError::field("crs"),
                   "PROJ offers no exact operation (only ballpark ones or ones whose grids are not "
                   "installed), refusing a silent approximation; candidates:" + describe_list(ops));
}

}  // namespace georeg::geo
