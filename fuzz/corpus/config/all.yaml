b: true
i: -5
u: 7
z: 123456789012
i8: -128
f: 0.25
d: 0.3
s: "quote \" and \\ and \n"
vd: [0.1, .inf, -.inf, 1e-300]
p: [477269.508, 5551009.575, 112.5]
m: b
inner:
  names: ["", a, "b, c"]
  ids: [1, -2, 3]
  q: [0, 0, 0.7071068, 0.7071068]
dataset:
  crs: "urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016"
  origin: [356000, 5655000, 40]
  lidar:
    rings: 16
    T_body_lidar:
      translation: [0.1, 0, 0.2]
      quaternion_xyzw: [1, 0, 0, 0]
  attitude:
    has_magnetometer: no
geo:
  height_mode: constant_offset
  height_offset_m: 47.3
