"""Stage `contact`: demonstrated hand-object contacts mapped onto robot collision links.

Library: `provenance` and `build` in src/contact/pipeline.py (the artifact store, src/app/store.py, calls
them); the algorithm is in approx.py.
"""
