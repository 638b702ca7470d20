"""Stage `contact`: demonstrated hand-object contacts mapped onto robot collision links.

Library entry: `ensure_contacts(cfg) -> Path` in src/contact/pipeline.py; the algorithm is in approx.py.
"""
