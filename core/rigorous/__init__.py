"""The rigorous method: a pinhole camera with DJI's lens model
(``projection``), the robust least-squares adjustment of its corrections
(``adjustment``, ``statistics``) and the calibration built on it
(``calibration``)."""
