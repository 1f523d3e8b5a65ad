# SO(3)/SE(3), cumulative cubic B-spline, point-set alignment (docs/architecture.md "geometry").
georeg_module(geometry
  SOURCES b_spline.cpp b_spline_fit.cpp alignment.cpp
  PUBLIC_DEPS georeg::common)
