<?xml version="1.0" encoding="UTF-8"?>
<!-- Feedthrough3: <T>_out = <T>_in for every FMI 3 type and for a Float64[3]
     array; outputs follow inputs as soon as they are set. The start values
     probe the limits of each type. Source: src/models/Feedthrough3.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Feedthrough3"
  description="Echoes an input of every FMI 3 type to an output"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{f279feff-e24f-4b89-a4a2-8bb7345e8c08}">
  <CoSimulation
    modelIdentifier="Feedthrough3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <TypeDefinitions>
    <EnumerationType name="Level">
      <Item name="Low" value="1"/>
      <Item name="Medium" value="2"/>
      <Item name="High" value="3"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float32 name="Float32_in" valueReference="1" causality="input" variability="continuous" start="3.4028234663852886e38"/>
    <Float32 name="Float32_out" valueReference="2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="Float64_in" valueReference="3" causality="input" variability="continuous" start="1.7976931348623157e308"/>
    <Float64 name="Float64_out" valueReference="4" causality="output" variability="continuous" initial="calculated"/>
    <Int8 name="Int8_in" valueReference="5" causality="input" variability="discrete" start="-128"/>
    <Int8 name="Int8_out" valueReference="6" causality="output" variability="discrete" initial="calculated"/>
    <UInt8 name="UInt8_in" valueReference="7" causality="input" variability="discrete" start="255"/>
    <UInt8 name="UInt8_out" valueReference="8" causality="output" variability="discrete" initial="calculated"/>
    <Int16 name="Int16_in" valueReference="9" causality="input" variability="discrete" start="-32768"/>
    <Int16 name="Int16_out" valueReference="10" causality="output" variability="discrete" initial="calculated"/>
    <UInt16 name="UInt16_in" valueReference="11" causality="input" variability="discrete" start="65535"/>
    <UInt16 name="UInt16_out" valueReference="12" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="Int32_in" valueReference="13" causality="input" variability="discrete" start="-2147483648"/>
    <Int32 name="Int32_out" valueReference="14" causality="output" variability="discrete" initial="calculated"/>
    <UInt32 name="UInt32_in" valueReference="15" causality="input" variability="discrete" start="4294967295"/>
    <UInt32 name="UInt32_out" valueReference="16" causality="output" variability="discrete" initial="calculated"/>
    <Int64 name="Int64_in" valueReference="17" causality="input" variability="discrete" start="-9007199254740993"/>
    <Int64 name="Int64_out" valueReference="18" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="UInt64_in" valueReference="19" causality="input" variability="discrete" start="18446744073709551615"/>
    <UInt64 name="UInt64_out" valueReference="20" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="Boolean_in" valueReference="21" causality="input" variability="discrete" start="true"/>
    <Boolean name="Boolean_out" valueReference="22" causality="output" variability="discrete" initial="calculated"/>
    <String name="String_in" valueReference="23" causality="input" variability="discrete">
      <Start value="hello"/>
    </String>
    <String name="String_out" valueReference="24" causality="output" variability="discrete" initial="calculated"/>
    <Binary name="Binary_in" valueReference="25" causality="input" variability="discrete">
      <Start value="0a0b"/>
    </Binary>
    <Binary name="Binary_out" valueReference="26" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="Enumeration_in" valueReference="27" declaredType="Level" causality="input" variability="discrete" start="3"/>
    <Enumeration name="Enumeration_out" valueReference="28" declaredType="Level" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="Float64_array_in" valueReference="29" causality="input" variability="continuous" start="0.1 -2.5 1e300">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Float64_array_out" valueReference="30" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="4" dependencies="3"/>
    <Output valueReference="6" dependencies="5"/>
    <Output valueReference="8" dependencies="7"/>
    <Output valueReference="10" dependencies="9"/>
    <Output valueReference="12" dependencies="11"/>
    <Output valueReference="14" dependencies="13"/>
    <Output valueReference="16" dependencies="15"/>
    <Output valueReference="18" dependencies="17"/>
    <Output valueReference="20" dependencies="19"/>
    <Output valueReference="22" dependencies="21"/>
    <Output valueReference="24" dependencies="23"/>
    <Output valueReference="26" dependencies="25"/>
    <Output valueReference="28" dependencies="27"/>
    <Output valueReference="30" dependencies="29"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies="7"/>
    <InitialUnknown valueReference="10" dependencies="9"/>
    <InitialUnknown valueReference="12" dependencies="11"/>
    <InitialUnknown valueReference="14" dependencies="13"/>
    <InitialUnknown valueReference="16" dependencies="15"/>
    <InitialUnknown valueReference="18" dependencies="17"/>
    <InitialUnknown valueReference="20" dependencies="19"/>
    <InitialUnknown valueReference="22" dependencies="21"/>
    <InitialUnknown valueReference="24" dependencies="23"/>
    <InitialUnknown valueReference="26" dependencies="25"/>
    <InitialUnknown valueReference="28" dependencies="27"/>
    <InitialUnknown valueReference="30" dependencies="29"/>
  </ModelStructure>
</fmiModelDescription>
