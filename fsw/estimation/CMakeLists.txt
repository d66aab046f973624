# (sources are added as the component is written)
