//! Closed forms (theory overlays and test targets). Filled in by the theory work.
