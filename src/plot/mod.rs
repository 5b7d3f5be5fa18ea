//! Figures, animations and the report (in progress).
