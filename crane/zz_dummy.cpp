namespace rfekit { int dummy_crane = 0; }
