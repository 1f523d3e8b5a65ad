# The canyon preset flown through a real CityGML tile: Berlin-Mitte sample (61 buildings, EPSG:25833), around its most sky-blocked streets.
# Paths are relative to the repository root (bench/pipeline/table_one.sh runs there; ../shared beside it).
# No DEM file: the simulator synthesises one from the buildings' ground surfaces.
base: canyon
name: "berlin-canyon"
description: "The canyon preset flown through a real CityGML tile: Berlin-Mitte sample (61 buildings, EPSG:25833), around its most sky-blocked streets."
city_source: files
city_files: ["../shared/data/citygml/berlin_open_data_sample_data.citygml"]
