namespace rfekit { int dummy_tools = 0; }
