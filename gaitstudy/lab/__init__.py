"""Lab data in (dissertation section 5.2.1): markers, force plates and gas exchange, joint angles
and moments by Winter's method, and the measured metabolic cost.

Errors are :class:`errors.LabDataError` (file, field, line, trial)."""
