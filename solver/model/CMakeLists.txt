# solver/model is header-only: the model template, its constraints and the AD scalars.
