"""Reading mission files: YAML with source positions, units, schema, STL expressions."""
