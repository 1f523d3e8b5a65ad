#include "georeg/geo/proj_handle.h"

namespace georeg::geo::detail {

ContextPtr make_context() {
  ContextPtr ctx(proj_context_create());
  proj_log_level(ctx.get(), PJ_LOG_NONE);
  proj_context_set_enable_network(ctx.get(), 0);
  return ctx;
}

PJ_CONTEXT* thread_context() {
  thread_local ContextPtr ctx = make_context();
  return ctx.get();
}

std::string last_error(PJ_CONTEXT* ctx) {
  const int err = proj_context_errno(ctx);
  if (err == 0) return "";
  const char* s = proj_context_errno_string(ctx, err);
  return s ? s : "PROJ error " + std::to_string(err);
}

PjPtr epsg_crs(PJ_CONTEXT* ctx, int code) {
  const std::string c = std::to_string(code);
  PjPtr p(proj_create_from_database(ctx, "EPSG", c.c_str(), PJ_CATEGORY_CRS, 0, nullptr));
  return p;
}

}  // namespace georeg::geo::detail
