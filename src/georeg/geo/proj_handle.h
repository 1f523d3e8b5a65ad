#pragma once
// RAII handles for PROJ objects (internal to the geo module).
#include <proj.h>

#include <memory>
#include <string>
#include <vector>

#include "georeg/geo/operation.h"

namespace georeg::geo::detail {

struct ContextDeleter {
  void operator()(PJ_CONTEXT* c) const { proj_context_destroy(c); }
};
struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
struct ListDeleter {
  void operator()(PJ_OBJ_LIST* l) const { proj_list_destroy(l); }
};
struct FactoryDeleter {
  PJ_CONTEXT* ctx = nullptr;
  void operator()(PJ_OPERATION_FACTORY_CONTEXT* f) const {
    proj_operation_factory_context_destroy(f);
  }
};
using ContextPtr = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;
using PjPtr = std::unique_ptr<PJ, PjDeleter>;
using ListPtr = std::unique_ptr<PJ_OBJ_LIST, ListDeleter>;
using FactoryPtr = std::unique_ptr<PJ_OPERATION_FACTORY_CONTEXT, FactoryDeleter>;

/// A fresh context: network off, PROJ's own logging silenced (errors are
/// reported through exceptions that quote proj_context_errno_string).
ContextPtr make_context();
/// The calling thread's lookup context (for database queries).
PJ_CONTEXT* thread_context();
/// Text of the context's last error ("" when none).
std::string last_error(PJ_CONTEXT* ctx);
/// A CRS from the EPSG database, or nullptr.
PjPtr epsg_crs(PJ_CONTEXT* ctx, int code);

/// Candidate operations source -> target (see list_operations); with
/// `ops_out`, the PJ objects too (bound to `ctx`), index-aligned.
std::vector<OperationInfo> collect_operations(PJ_CONTEXT* ctx, const std::string& source,
                                              const std::string& target, std::vector<PjPtr>* ops_out);
/// The list as indented lines for error / log messages.
std::string describe_operations(const std::vector<OperationInfo>& ops);

}  // namespace georeg::geo::detail
