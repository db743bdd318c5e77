//! Compiles a checked `.ctask` model into the hierarchical action graph.
