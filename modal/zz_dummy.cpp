namespace rfekit { int dummy_modal = 0; }
