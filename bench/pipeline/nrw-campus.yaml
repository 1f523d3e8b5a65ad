# The campus preset flown through a real CityGML tile: NRW tile Köln (1 km², 221 buildings).
# Paths are relative to the repository root (bench/pipeline/table_one.sh runs there; ../shared beside it).
# No DEM file: the simulator synthesises one from the buildings' ground surfaces.
base: campus
name: "nrw-campus"
description: "The campus preset flown through a real CityGML tile: NRW tile Köln (1 km², 221 buildings)."
city_source: files
city_files: ["../shared/data/citygml/LoD2_32_356_5655_1_NW.gml"]
