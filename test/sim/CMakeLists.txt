# (tests are added as the component is written)
