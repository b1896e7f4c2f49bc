"""The interactive side of DirectGeo: the photo dock, its photo view, the map
tools and what they draw on the canvas.  Every computation is in ``core``;
these modules only show and collect."""
