# The canyon preset flown through a real CityGML tile: NRW tile Köln, around its most sky-blocked streets.
# Paths are relative to the repository root (bench/pipeline/table_one.sh runs there; ../shared beside it).
# No DEM file: the simulator synthesises one from the buildings' ground surfaces.
base: canyon
name: "nrw-canyon"
description: "The canyon preset flown through a real CityGML tile: NRW tile Köln, around its most sky-blocked streets."
city_source: files
city_files: ["../shared/data/citygml/LoD2_32_356_5655_1_NW.gml"]
