"""Stage `contact`: demonstrated hand-object contacts mapped onto robot collision links."""
