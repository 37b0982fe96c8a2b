// Table 1 laws: see drag_law.h.
